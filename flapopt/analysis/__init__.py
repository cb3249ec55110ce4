"""Analyses of models: statics, linearisation and frequency response."""
