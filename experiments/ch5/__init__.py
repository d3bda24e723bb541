"""Chapter 5 pipeline (thesis 5.1, 5.2)."""
