"""The used passes as a calendar: ``passes.ics`` (RFC 5545, through ``icalendar``).

One VEVENT per used pass of a satellite over a station, from AOS to LOS (UTC), so that a
ground-station crew can subscribe to its own passes: the LOCATION is the station, the
SUMMARY says who sends what, the DESCRIPTION carries the antenna pointing (azimuth and
elevation at AOS, culmination and LOS), the radio, rate, bits, energy and link margin of the
plan.  UIDs are stable across runs of the same plan (satellite, station and AOS), so a
calendar client updates a pass instead of duplicating it.
"""
from __future__ import annotations

from datetime import datetime, timezone

__all__ = ["passes_calendar"]


def _utc(text: str, up: bool = False) -> datetime:
    """A ``passes.csv`` time (to the millisecond) as a calendar time (RFC 5545 DATE-TIME has
    whole seconds): AOS rounded down, LOS up (``up``), so the event holds the whole pass."""
    from datetime import timedelta
    when = datetime.strptime(text, "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=timezone.utc)
    whole = when.replace(microsecond=0)
    return whole + timedelta(seconds=1) if up and whole < when else whole


def _description(row: dict) -> str:
    margin = "n/a (fixed rate)" if row.get("margin_db") is None else f"{row['margin_db']:.1f} dB"
    return "\n".join([
        f"AOS az {row['aos_azimuth_deg']:.1f} deg el {row['aos_elevation_deg']:.1f} deg",
        f"max {row['max_utc']} az {row['max_azimuth_deg']:.1f} deg el {row['max_elevation_deg']:.1f} deg",
        f"LOS az {row['los_azimuth_deg']:.1f} deg el {row['los_elevation_deg']:.1f} deg",
        f"radio {row['radio']}, {row['rate_bps']:.0f} bit/s for {row['tx_s']:.0f} s",
        f"{row['bits'] / 1e6:.3f} Mbit, {row['energy_j'] / 3600:.3f} Wh, link margin {margin}",
    ])


def passes_calendar(pass_rows: list[dict], plan_name: str, stamp_utc: datetime | None = None) -> str:
    """The iCalendar text of the used passes of :func:`swarmsched.report.tables.pass_rows`.

    Parameters
    ----------
    pass_rows : rows of ``passes.csv``; only those with ``used`` become events
    plan_name : shown in the calendar name (X-WR-CALNAME) and the product id
    stamp_utc : DTSTAMP of every event (RFC 5545 3.8.7.2: when the object was created);
        now when None
    """
    from icalendar import Calendar, Event

    stamp = stamp_utc or datetime.now(timezone.utc).replace(microsecond=0)
    cal = Calendar()
    cal.add("prodid", "-//swarmsched//plan passes//EN")
    cal.add("version", "2.0")
    cal.add("calscale", "GREGORIAN")
    cal.add("x-wr-calname", f"{plan_name}: passes")
    for row in pass_rows:
        if not row["used"]:
            continue
        ev = Event()
        aos = _utc(row["aos_utc"])
        ev.add("uid", f"{row['satellite']}-{row['station']}-{aos:%Y%m%dT%H%M%SZ}@swarmsched")
        ev.add("dtstamp", stamp)
        ev.add("dtstart", aos)
        ev.add("dtend", _utc(row["los_utc"], up=True))
        ev.add("summary", f"{row['satellite']} -> {row['station']}: {row['bits'] / 1e6:.2f} Mbit ({row['radio']})")
        ev.add("location", row["station"])
        ev.add("description", _description(row))
        ev.add("categories", [row["satellite"], row["station"]])
        cal.add_component(ev)
    return cal.to_ical().decode("utf-8")
