"""Face-emotion stimulus service: line-drawing faces from anthropometry, FACS and an AND-OR grammar."""

__version__ = "1.3.0"
