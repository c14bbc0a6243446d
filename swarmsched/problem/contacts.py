"""Station sharing by contacts: a satellite's pass over a station, cut where passes overlap.

A *contact* is one satellite's pass over one station (a maximal run of steps where a
link to it closes).  On each station the starts and stops of all its passes are the
event times of a sweep; every pass is cut at the event times that fall inside it, so
that two *pieces* of one station either span the same steps or none in common.  The
pieces over one elementary interval of a station are then a maximal clique of the
interval graph of the station's contacts (Eddy, Ho & Kochenderfer's ground-station
MILP writes antenna capacity over such cliques), and station exclusivity is one row per
clique with two or more pieces: ``sum u <= 1`` over the pieces' use binaries ``u``.

A satellite may hand a station over only where a piece ends (another pass starts or
stops); each piece it starts using after a piece of the same pass it did not use is a
re-acquisition and carries the radio's set-up energy and time (a piece that starts its
pass carries the pass's own set-up, :func:`swarmsched.program.families.add_passes`).  The
step model (``station_shared`` / ``station_owner`` rows) lets the owner change at any step
end at no cost, so its optimum is at least the contact model's; the difference is the
mid-piece hand-overs (and, with set-up, the re-acquisitions).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarmsched.problem.problem import find_passes

__all__ = ["Contacts", "find_contacts"]


@dataclass
class Contacts:
    """Pieces of contacts and their cliques (all arrays (P,) over pieces).

    ``satellite, station, start, stop`` the piece (``stop`` exclusive, in steps),
    ``contact`` the pass it belongs to (fleet numbering), ``first`` whether it starts its
    pass, ``clique`` the clique it is in (-1: no other satellite can use the station
    then), ``piece_id`` its number in the fleet's pieces (kept by :meth:`select`).
    """

    satellite: np.ndarray
    station: np.ndarray
    start: np.ndarray
    stop: np.ndarray
    contact: np.ndarray
    first: np.ndarray
    clique: np.ndarray
    piece_id: np.ndarray
    n_cliques: int
    n_sat: int

    def __len__(self) -> int:
        return int(self.satellite.size)

    @property
    def shared(self) -> np.ndarray:
        """(P,) bool: pieces of a contact that has a piece in a clique (they get a ``u``)."""
        hit = np.zeros(int(self.contact.max(initial=-1)) + 1, bool)
        hit[self.contact[self.clique >= 0]] = True
        return hit[self.contact] if self.contact.size else np.zeros(0, bool)

    def select(self, sats) -> "Contacts":
        """The pieces of satellites ``sats`` (renumbered 0..), fleet clique and piece ids kept."""
        sats = np.asarray(sats, int)
        new = np.full(self.n_sat, -1)
        new[sats] = np.arange(sats.size)
        keep = np.flatnonzero(new[self.satellite] >= 0)
        return Contacts(new[self.satellite[keep]], self.station[keep], self.start[keep], self.stop[keep],
                        self.contact[keep], self.first[keep], self.clique[keep], self.piece_id[keep],
                        self.n_cliques, int(sats.size))

    def index(self, n_steps: int, n_stations: int) -> np.ndarray:
        """(S, T, G) int: the piece of each in-contact step, -1 elsewhere."""
        out = np.full((self.n_sat, n_steps, n_stations), -1, np.int64)
        lengths = self.stop - self.start
        pid = np.repeat(np.arange(len(self)), lengths)
        offs = np.arange(lengths.sum()) - np.repeat(np.cumsum(lengths) - lengths, lengths)
        out[self.satellite[pid], self.start[pid] + offs, self.station[pid]] = pid
        return out

    def clique_members(self) -> tuple[np.ndarray, np.ndarray]:
        """``(clique, piece)`` pairs of every piece in a clique, sorted by clique."""
        sel = np.flatnonzero(self.clique >= 0)
        order = np.argsort(self.clique[sel], kind="stable")
        return self.clique[sel][order], sel[order]


def find_contacts(in_contact: np.ndarray) -> Contacts:
    """Contacts and cliques of ``in_contact`` (S, T, G) bool (where a link closes): one
    sweep over each station's start and stop events."""
    on = np.asarray(in_contact) > 0
    S, T, G = on.shape
    passes = find_passes(on.astype(float))
    parts = []
    for g in range(G):
        mine = np.flatnonzero(passes.station == g)
        if not mine.size:
            continue
        events = np.unique(np.concatenate([passes.start[mine], passes.stop[mine]]))
        for i in mine:
            a, b = passes.start[i], passes.stop[i]
            cuts = events[(events >= a) & (events < b)]
            ends = np.r_[cuts[1:], b]
            parts.append((np.full(cuts.size, i), cuts, ends))
    if parts:
        contact = np.concatenate([c for c, _, _ in parts]).astype(np.int64)
        start = np.concatenate([a for _, a, _ in parts]).astype(np.int64)
        stop = np.concatenate([b for _, _, b in parts]).astype(np.int64)
    else:
        contact = start = stop = np.zeros(0, np.int64)
    sat, sta = passes.satellite[contact], passes.station[contact]
    first = start == passes.start[contact]
    # pieces of one station over the same elementary interval: one clique where two or more
    keys, inv, counts = np.unique(sta * (T + 1) + start, return_inverse=True, return_counts=True)
    multi = counts >= 2
    clique_of_key = np.where(multi, np.cumsum(multi) - 1, -1)
    clique = clique_of_key[inv] if inv.size else np.zeros(0, np.int64)
    return Contacts(sat.astype(np.int64), sta.astype(np.int64), start, stop, contact, first,
                    clique.astype(np.int64), np.arange(contact.size), int(multi.sum()), S)
