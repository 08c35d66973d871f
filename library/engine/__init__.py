"""Engine gas path: nodes carrying (Pt, Tt, far), map-based turbomachines, burners, ducts, nozzles and the
flight condition. See docs/engine.md."""
