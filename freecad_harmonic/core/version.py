"""The program's version (package.xml carries the same; tests/cad/test_install.py compares them)."""
VERSION = "0.4.0"
