"""Configuration: validation with one clear message per key, and the cross-field rules."""
