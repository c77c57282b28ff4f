"""Proof files (rprsym-proof/1) and their independent checker."""
