"""Peers of the ViscoelasticSpine FMU: what a user could use instead (bench/run.py times them)."""
