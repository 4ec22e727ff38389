"""Configuration: validation with one clear message per key, cross-field rules, units."""
