// SPDX-License-Identifier: MIT
#include "io/output_layout.hpp"

namespace bpm {

const std::vector<DatasetDoc>& dataset_docs() {
  static const std::vector<DatasetDoc> docs = {
      {"/history/step", "-", "step number of the row"},
      {"/history/time", "s", "simulated time"},
      {"/history/dt", "s", "time step of the step that ended at this row"},
      {"/history/kinetic_energy", "J", "kinetic energy of the free balls, translation and rotation"},
      {"/history/unbalanced_ratio", "1", "mean unbalanced force over mean contact force"},
      {"/history/contacts", "1", "touching ball pairs"},
      {"/history/bonds", "1", "intact parallel bonds"},
      {"/history/cracks", "1", "bonds broken so far"},
      {"/history/walls/*/point", "m", "the wall's reference point"},
      {"/history/walls/*/force", "N", "resultant force of the balls on the wall"},
      {"/history/walls/*/stress", "Pa", "normal stress on the wall's loaded area, compression positive"},
      {"/history/walls/*/radius", "m", "the wall's radius (a cylinder's, which its servo moves; a disc's; 0 for a plane)"},
      {"/history/walls/*/contacts", "1", "balls touching the wall"},
      {"/history/walls/*/speed_factor", "1", "the slowed wall's speed as a fraction of its prescribed speed"},
      {"/history/energy/boundary_work", "J", "work done by the walls on the balls since the start"},
      {"/history/energy/body_work", "J", "work of gravity and of velocity-controlled balls since the start"},
      {"/history/energy/kinetic", "J", "kinetic energy of all balls"},
      {"/history/energy/contact_strain", "J", "strain energy stored in linear contacts, ball-wall contacts included"},
      {"/history/energy/bond_strain", "J", "strain energy stored in parallel bonds and smooth-joint contacts"},
      {"/history/energy/friction", "J", "energy dissipated by Coulomb slip since the start"},
      {"/history/energy/damping", "J", "energy dissipated by local damping since the start"},
      {"/history/energy/bond_break", "J", "strain energy released by broken bonds since the start"},
      {"/history/energy/lost_contact", "J", "strain energy of contacts that opened between two steps"},
      {"/history/energy/residual", "J", "work in + energy at the start - stored - dissipated (the ledger's closure error)"},
      {"/history/energy/quiet_boundary", "J", "energy taken out by the quiet boundary's dashpots since the start"},
      {"/history/energy/joint_zone/friction", "J", "the part of friction done at contacts in monitors.joint_zone"},
      {"/history/energy/joint_zone/slip", "m", "slip distance summed over the joint zone's slipping contacts since the start"},
      {"/history/energy/joint_zone/rolling", "m", "rolling distance R* |relative rotation| summed over its touching contacts"},
      {"/history/energy/joint_zone/contacts", "1", "touching contacts in the joint zone"},
      {"/history/energy/joint_zone/slipping", "1", "of them, those at the Coulomb limit this step"},
      {"/history/energy/joint_zone/fast_slip", "m", "the part of its slip at contacts slipping faster than monitors.slip_events.slip_rate"},
      {"/history/energy/joint_zone/slip_vector", "m", "net slip: the slip vectors of its slipping contacts summed, oriented along the zone's normal"},
      {"/history/energy/joint_zone/fast_slip_vector", "m", "the part of the net slip at contacts slipping faster than slip_rate"},
      {"/history/groups/*/mean_position", "m", "mean centre of the group's balls"},
      {"/history/groups/*/mean_radial_distance", "m", "mean distance of the group's balls from the z axis"},
      {"/cracks/step", "-", "step at which the bond broke"},
      {"/cracks/time", "s", "time at which the bond broke"},
      {"/cracks/position", "m", "contact point of the broken bond"},
      {"/cracks/normal", "1", "unit contact normal, from the lower ball id to the higher (docs/physics.md 0)"},
      {"/cracks/radius", "m", "bond radius"},
      {"/cracks/balls", "-", "ids of the two balls"},
      {"/cracks/mode", "-", "0 tension, 1 shear"},
      {"/cracks/sigma", "Pa", "peak normal stress of the bond at failure, tension positive"},
      {"/cracks/tau", "Pa", "peak shear stress of the bond at failure"},
      {"/cracks/Fn", "N", "normal force of the bond at failure, compression positive"},
      {"/cracks/Fs", "N", "magnitude of the bond's shear force at failure"},
      {"/cracks/Mt", "N m", "twisting moment of the bond at failure"},
      {"/cracks/Mb", "N m", "magnitude of the bond's bending moment at failure"},
      {"/cracks/energy", "J", "strain energy the bond held when it broke"},
      {"/receivers/time", "s", "sample times, the midpoint t - dt/2 of every receiver_interval-th step"},
      {"/receivers/*/velocity", "m/s", "the receiver ball's velocity, x east, y north, z up; float64, or float32 under output.receiver_dtype"},
      {"/receivers/*/displacement", "m", "the receiver ball's displacement from its position at the start; float64, or float32 under output.receiver_dtype"},
      {"/events/t_start", "s", "time of the event's first crack"},
      {"/events/t_end", "s", "time the event closed"},
      {"/events/step", "-", "step of the event's first crack"},
      {"/events/location", "m", "centroid of the event's cracks"},
      {"/events/tensor", "N m", "moment tensor of largest scalar moment: xx, yy, zz, xy, xz, yz"},
      {"/events/M0", "N m", "scalar moment"},
      {"/events/Mw", "1", "moment magnitude"},
      {"/events/cracks", "1", "cracks of the event"},
      {"/events/tension", "1", "tensile cracks of the event"},
      {"/events/shear", "1", "shear cracks of the event"},
      {"/events/kinetic_energy", "J", "rise of the whole sample's kinetic energy over the event (concurrent events see it each)"},
      {"/events/kinetic_energy_per_crack", "J", "whole-sample kinetic energy rise summed per crack, as the thesis did"},
      {"/events/kinetic_energy_sphere", "J", "rise of the kinetic energy inside the measurement sphere"},
      {"/events/kanamori_energy", "J", "radiated energy from Mw (Kanamori)"},
      {"/events/kinetic_energy_once", "J", "the event's share of the busy period's whole-sample rises (no joule counted twice)"},
      {"/events/kinetic_energy_sphere_once", "J", "rises of the balls the event claimed in its sphere (no joule counted twice)"},
      {"/slip_events/t_start", "s", "time of the event's first slip"},
      {"/slip_events/t_end", "s", "time the event closed"},
      {"/slip_events/step", "-", "step of the event's first slip"},
      {"/slip_events/location", "m", "centroid of the event's slips (a slip counted once per step it lasts)"},
      {"/slip_events/tensor", "N m", "moment tensor of largest scalar moment: xx, yy, zz, xy, xz, yz"},
      {"/slip_events/M0", "N m", "scalar moment"},
      {"/slip_events/Mw", "1", "moment magnitude"},
      {"/slip_events/slips", "1", "slips of the event: contacts and steps at which a joint-zone contact slipped faster than slip_rate"},
      {"/slip_events/kinetic_energy", "J", "rise of the whole sample's kinetic energy over the event (concurrent events see it each)"},
      {"/slip_events/kinetic_energy_per_slip", "J", "whole-sample kinetic energy rise summed per slip"},
      {"/slip_events/kanamori_energy", "J", "radiated energy from Mw (Kanamori)"},
      {"/slip_events/kinetic_energy_once", "J", "the event's share of the busy period's whole-sample rises (no joule counted twice)"},
      {"/snapshots/*/position", "m", "ball centres"},
      {"/snapshots/*/velocity", "m/s", "ball velocities (half-step)"},
      {"/snapshots/*/spin", "rad/s", "ball angular velocities (half-step)"},
      {"/snapshots/*/force", "N", "resultant force on each ball"},
      {"/snapshots/*/radius", "m", "ball radii"},
      {"/snapshots/*/group", "-", "bit mask of the ball's groups (bits in /groups)"},
      {"/snapshots/*/fixed", "-", "1 for a velocity-controlled ball"},
      {"/snapshots/*/bonds/balls", "-", "ids of the two balls of each parallel bond"},
      {"/snapshots/*/bonds/intact", "-", "1 intact, 0 broken"},
      {"/snapshots/*/bonds/normal_force", "N", "normal force of each bond, compression positive"},
      {"/balls/position", "m", "ball centres of the sample"},
      {"/balls/radius", "m", "ball radii of the sample"},
      {"/balls/group", "-", "bit mask of each ball's groups"},
      {"/bonds/balls", "-", "ids of the two balls of each intact parallel bond"},
  };
  return docs;
}

namespace {
/// "/a/*/c" matches "/a/b/c": "*" stands for one path component.
bool matches(const char* pattern, const std::string& path) {
  std::size_t i = 0;
  for (const char* p = pattern; *p; ++p) {
    if (*p == '*') {
      while (i < path.size() && path[i] != '/') ++i;
    } else {
      if (i >= path.size() || path[i] != *p) return false;
      ++i;
    }
  }
  return i == path.size();
}
}  // namespace

const DatasetDoc* dataset_doc(const std::string& path) {
  for (const DatasetDoc& d : dataset_docs())
    if (matches(d.path, path)) return &d;
  return nullptr;
}

}  // namespace bpm
