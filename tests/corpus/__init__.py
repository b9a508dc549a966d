"""The corpus check: public SPICE decks run through netc and ngspice 39, deck by deck (see docs/testing.md)."""
