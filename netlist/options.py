"""The ``.options`` names ngspice 39 knows; netc accepts them all and warns about any other."""

__all__ = ["KNOWN_OPTIONS"]

KNOWN_OPTIONS = frozenset(
    """
    abstol acct autostop badmos3 bypass chgtol convabsstep convstep cshunt defad defas defl defw
    gmin gminsteps indverbosity interp itl1 itl2 itl3 itl4 itl5 itl6 keepopinfo klu list maxeviter
    maxopalter maxord maxwarns method noacct noinit noopac noopalter noopiter nomod nopage node
    opts pivrel pivtol ramptime reltol rshunt savecurrents scale seed seedinfo sparse srcsteps
    temp tnom trtol vntol warn xmu post ingold numdgt brief
    """.split()
)
