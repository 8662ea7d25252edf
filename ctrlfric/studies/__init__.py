"""Studies built on many designs: sweeps, the switching map (Figure 10), the
pulse-width comparison (Figure 16), the residual-energy sweep (Figure 12), the
range-robust trade-off and the paper's examples."""
