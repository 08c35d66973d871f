"""hitecc: declarative transient network solver for TBCC propulsion systems."""

__version__ = "0.1.0"
