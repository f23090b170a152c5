"""Worlds to run trees in: cell descriptions and the kinematic ``dryrun`` backend."""
