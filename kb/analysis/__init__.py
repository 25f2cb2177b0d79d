"""Grounding-depth analysis: how deep each word's grounding goes, and what a dictionary full of
cycles must ground directly (kernel, core, satellites, a minimum grounding set)."""
