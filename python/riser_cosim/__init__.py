"""riser-cosim's Python side: `riser_cosim.sweep` runs `cosim sweep` files on Dask."""
__version__ = "0.1.0"
