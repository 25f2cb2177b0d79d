"""Simulated bodies that run plans of motor programs (PyBullet, imported only when needed)."""
