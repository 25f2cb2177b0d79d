"""The workflows, as Python calls: each joins kb, net and sim, returns data, prints nothing.

The ``kb`` command is a thin layer over these functions: it parses, calls one, renders.
"""
