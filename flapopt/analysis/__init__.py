"""Analyses of models: statics, linearisation and frequency response (`statics`,
`linear`); periodic steady states by collocation (`collocation`, `periodic`), their
continuation in frequency (`continuation`), time integration (`simulation`) and what an
orbit reports (`orbit_report`)."""
