"""Studies over many designs: grids and samples of spec and sheet parameters (``grid``), one design
solved as a pure task (``task``), rows kept as they finish (``store``), and Dask to run them (``engine``).
``jobs.sweep`` puts them together; ``rebo sweep`` is its command."""
