"""Runners for the peer renderers that the workflow times and compares beside tetcast."""
