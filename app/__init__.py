"""Face-emotion stimulus service: line-drawing faces from anthropometry, FACS and an AND-OR grammar."""

__version__ = "1.2.0"
