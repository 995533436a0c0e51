"""What a run means: slip events, regimes, the conditions C1-C3, real
faults and the cost of a sweep point."""
