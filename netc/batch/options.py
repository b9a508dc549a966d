"""What a batch's ``--sweep``, ``--tstep`` and ``--tstop`` ask: analysis cards that stand in for each netlist's own.

The single commands take a sweep or a stop time over the netlist's card; a
batch does the same to every netlist, so that ``ac``, ``noise`` and ``tran``
also run on netlists that have no such card. The options become cards of the
circuit (`Options.apply`), the last of a kind, which every analysis reads as
the netlist's own: so the result of a netlist is the result the single command
gives with the same options.
"""

from __future__ import annotations

import dataclasses

from netc.netlist.analysis_cards import NoiseAnalysis
from netc.netlist.circuit import AcSweep, Circuit, Transient

__all__ = ["Options", "POINTS"]

#: intervals of the time grid when ``--tstop`` is given and neither ``--tstep`` nor a ``.tran`` card says the step
POINTS = 1000


@dataclasses.dataclass(frozen=True)
class Options:
    """The analysis options of a batch run.

    Attributes
    ----------
    sweep : the frequency sweep ``(variation, points, fstart [Hz], fstop [Hz])`` of ``ac`` and ``noise``
        (``.ac``'s; a ``.noise`` card keeps its output and source), or None: the netlist's cards
    tstep, tstop : the time step and stop time [s] of ``tran``, or None: the netlist's ``.tran``
        (with ``tstop`` alone on a netlist without ``.tran``, the step is ``tstop / POINTS``)
    """

    sweep: tuple[str, int, float, float] | None = None
    tstep: float | None = None
    tstop: float | None = None

    def apply(self, circuit: Circuit) -> Circuit:
        """``circuit`` with the cards these options stand for added after its own (the last card of a kind counts)."""
        cards = []
        if self.sweep is not None:
            cards.append(AcSweep(*self.sweep))
            noise = circuit.analysis(NoiseAnalysis)
            if noise is not None:
                cards.append(
                    dataclasses.replace(noise, **dict(zip(("variation", "points", "fstart", "fstop"), self.sweep)))
                )
        if self.tstep is not None or self.tstop is not None:
            card = circuit.analysis(Transient)
            tstop = self.tstop if self.tstop is not None else card.tstop if card else None
            tstep = self.tstep if self.tstep is not None else card.tstep if card else None
            if tstop is not None:
                tstep = tstep if tstep is not None else tstop / POINTS
                cards.append(dataclasses.replace(card, tstep=tstep, tstop=tstop) if card else Transient(tstep, tstop))
        return dataclasses.replace(circuit, analyses=circuit.analyses + tuple(cards)) if cards else circuit

    def to_json(self) -> dict:
        """``{"sweep": [variation, points, fstart, fstop] | null, "tstep": float | null, "tstop": float | null}``."""
        return {"sweep": list(self.sweep) if self.sweep else None, "tstep": self.tstep, "tstop": self.tstop}
