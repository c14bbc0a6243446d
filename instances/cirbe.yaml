# CIRBE worst-case study (seed 000 Sec. VIII): 97 deg, 500 km polar orbit, one day.
name: cirbe
description: CIRBE, one day in a 97 deg, 500 km circular orbit near beta = 0 (seed 000 Sec. VIII)
start_utc: "2023-03-20T12:00:00Z"    # assumption: near the March equinox, the Sun near RA 0
duration_s: 86400
step_s: 60
shadow_model: conical
spacecraft:
  - name: CIRBE
    model: ../models/cirbe.yaml
    orbit:
      elements:
        epoch_utc: "2023-03-20T12:00:00Z"
        altitude_km: 500.0            # seed 000 Sec. VIII: 500 km
        eccentricity: 0.0             # seed 000 Sec. VIII: circular (assumption: e = 0)
        inclination_deg: 97.0         # seed 000 Sec. VIII: 97 deg
        raan_deg: 0.0                 # assumption: the orbit plane contains the equinox Sun direction, beta ~ 0 (the worst case of Sec. VIII)
        arg_perigee_deg: 0.0
        mean_anomaly_deg: 0.0
        bstar: 0.0
ground_stations:
  - name: boulder
    lat_deg: 40.01                    # LASP, Boulder, CO
    lon_deg: -105.24
    altitude_m: 1600
    min_elevation_deg: 10             # assumption
    radios: [sband, uhf]
    rx_gain_dbi: 30.0                 # assumption: S-band dish
    system_noise_temperature_k: 300.0 # assumption
    rx_gain_dbi_by_radio: {sband: 30.0, uhf: 14.0}   # assumption
