from sclint.cli import entry_point

entry_point()
