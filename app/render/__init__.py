"""Curves to images: spline-to-Bezier conversion, SVG writing and PNG rasterization."""
