"""Figures: results' clearance and mapping curves, one replication's trace (lane, land), and the
study report's panels. matplotlib is imported only when a figure is drawn."""
