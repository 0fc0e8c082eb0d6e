"""The virtual test and a lab's calibration: the test a machine would record, a lab's records, the fits."""
