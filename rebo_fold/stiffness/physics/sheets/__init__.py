"""The sheet and its creases: the sheet value, the named sheets, the packaged calibrations."""
