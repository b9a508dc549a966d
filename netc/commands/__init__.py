"""One module per ``netc`` command; see ``netc.cli`` for the protocol they follow."""
