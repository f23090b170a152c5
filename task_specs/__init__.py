"""Specs, subtree libraries and cell descriptions that ship with tactree (package data)."""
