"""Chapter 4 pipeline (thesis 4.2-4.6)."""
