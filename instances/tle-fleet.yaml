# Three RAX-class 3U CubeSats flown from the element sets and station list a team has on
# disk: a 3LE file (as CelesTrak / Space-Track serve them) and a stations CSV.  File paths
# are relative to this file.
# three-sats.tle is synthetic (catalogue numbers 99101-99103 are not real objects): three
# sun-synchronous orbits, two 520 km satellites 120 deg apart in one plane and a 480 km one
# in another, epoch 2024-03-19 12:00 UTC, half a day before start_utc.  three-sats.json holds
# the same element sets as CelesTrak OMM JSON (omm_file: three-sats.json takes it instead).
name: tle-fleet
description: three 3U CubeSats from a 3LE file, stations from a CSV
start_utc: "2024-03-20T00:00:00Z"   # assumption: the day after the element sets' epoch
duration_s: 21600                   # six hours, four orbits
step_s: 60                          # as rax-1day
shadow_model: conical
spacecraft:
  - name: DEMOSAT-1
    model: ../models/rax.yaml       # seed 002's RAX: a 3U CubeSat with UHF and S-band
    orbit: {tle_file: three-sats.tle, satellite: DEMOSAT-1}    # by name
  - name: DEMOSAT-2
    model: ../models/rax.yaml
    orbit: {tle_file: three-sats.tle, satellite: 99102}        # by catalogue number
  - name: DEMOSAT-3
    model: ../models/rax.yaml
    orbit: {omm_file: three-sats.json, satellite: DEMOSAT-3}   # CelesTrak OMM JSON
ground_stations_file: stations-example.csv
targets:
  - name: poker-flat-isr
    lat_deg: 65.13                  # as rax-1day: Poker Flat ISR, Alaska
    lon_deg: -147.47
    radius_km: 1200                 # seed 002 Sec. IV-C: 2,400 km diameter zone
