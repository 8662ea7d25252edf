"""The problem: plants, friction, the manoeuvre, user constraints, sensitivity and
range-robust augmentations, the equivalent control of Eq. (15), and the plant's
response between samples.  Imports nothing above itself."""
