"""Type stubs of the compiled module ``humanoid_balance._native``."""

__version__: str
