// SPDX-License-Identifier: MIT
// What every dataset of a run or sample file is: its units and a description, written as the attributes
// `units` and `description` of the dataset (docs/output.md has the same table; tests/python/test_docs.py
// checks that every path here is listed there).
#pragma once
#include <string>
#include <vector>

namespace bpm {

struct DatasetDoc {
  const char* path;  ///< path in the file; "*" stands for one name (a wall, group, receiver or snapshot)
  const char* units; ///< SI units, "1" for a count or ratio, "-" for a flag or an index
  const char* description;
};

/// Every dataset the solver writes.
const std::vector<DatasetDoc>& dataset_docs();
/// The entry whose path matches `path`, or null.
const DatasetDoc* dataset_doc(const std::string& path);

}  // namespace bpm
