# RAX one-day mission of seed 002 Sec. IV-C with the data-rate factor f_dr = 4 of Sec. V-B-1 (Fig. 5):
# rates and transmit power scale together.  Same as rax-1day.yaml otherwise.
name: rax-1day-fdr4
description: RAX, one day, data-rate factor f_dr = 4 on both radios (seed 002 Sec. V-B-1, Fig. 5)
start_utc: "2009-05-28T00:00:00Z"   # seed 002 Table 1: t_o = May 28, 2009 0:00:00.00 UTCG
duration_s: 86400                   # seed 002 Sec. IV-C: "a twenty-four hour period"
step_s: 60                          # assumption: 1 min resolves 10-15 min passes and the zone crossings
shadow_model: conical
spacecraft:
  - name: RAX
    model: ../models/rax.yaml
    mission_year: 0
    radio_overrides: {uhf: {f_dr: 4}, sband: {f_dr: 4}}   # seed 002 Sec. V-B-1: f_dr = 4
    orbit:
      elements:
        # assumption: a representative RAX orbit.  seed 002 gives none (its simulation predates the
        # 2010 launch); RAX-1 flew a ~72 deg,
        # ~650 x 700 km orbit.  a = 6378.135 + (650 + 700)/2 km, e = 25 / 7053.135.
        epoch_utc: "2009-05-28T00:00:00Z"
        semi_major_axis_km: 7053.135
        eccentricity: 0.003545
        inclination_deg: 72.0
        raan_deg: 100.0             # assumption: arbitrary plane
        arg_perigee_deg: 0.0        # assumption
        mean_anomaly_deg: 0.0       # assumption
        bstar: 0.0                  # assumption: no drag over one day
ground_stations:
  - name: ann-arbor
    lat_deg: 42.17                  # seed 002 Sec. IV-C / Fig. 4: 42.17 N
    lon_deg: -83.45                 # seed 002: 83.45 W
    altitude_m: 280                 # assumption: Ann Arbor ground elevation (~280 m)
    min_elevation_deg: 10           # seed 002 Fig. 4: minimum elevation 10 deg
    radios: [uhf]                   # seed 002 Sec. IV-C: UHF at the University of Michigan
    fixed_rate_bps: {uhf: 9600}     # seed 002 Sec. IV-C: 9600 bit/s
  - name: sri
    lat_deg: 37.25                  # seed 002 Sec. IV-C / Fig. 4: 37.25 N
    lon_deg: -122.9                 # seed 002: 122.9 W (as printed; lies just off the California coast)
    altitude_m: 0                   # assumption
    min_elevation_deg: 10           # seed 002 Fig. 4
    radios: [sband]                 # seed 002 Sec. IV-C: SRI has gain at 2.4 GHz
    fixed_rate_bps: {sband: 115200} # seed 002 Sec. IV-C: 115.2 kbit/s
targets:
  - name: poker-flat-isr
    lat_deg: 65.13                  # Poker Flat ISR (PFISR), Alaska: 65.13 N
    lon_deg: -147.47                # 147.47 W
    radius_km: 1200                 # seed 002 Sec. IV-C: 2,400 km diameter experimental zone
