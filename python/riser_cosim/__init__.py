"""riser-cosim's Python side: `riser_cosim.sweep` runs `cosim sweep` files on Dask;
`riser_cosim.fmpy_ssp` runs the shipped scenario archives in FMPy's SSP simulator with cosim's answer."""
__version__ = "0.1.0"
