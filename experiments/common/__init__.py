"""What every chapter pipeline shares: scenes as data written as TOML, the run recipe, calibration."""
