"""``python -m tactree`` runs the CLI."""

from tactree.cli import main

main()
