"""The chapter pipelines: one package per thesis chapter, and common/, the layer they share."""
