# Three SWARM-EX spacecraft in a SCI experiment (seed 000 Sec. III-IV), one week.
name: swarmex-sci
description: SWARM-EX swarm of three, SCI experiment, seven days, Boulder ground station (seed 000)
start_utc: "2024-03-20T00:00:00Z"   # assumption: seed 000 gives no epoch (nominal launch Q4 2023); a date after launch
duration_s: 604800                  # seven days
step_s: 60                          # assumption
shadow_model: conical
# Orbit: seed 000 Eq. 2: x(0) = (6798.14 km, 0.001, 52 deg, 45 deg, 90 deg, 0 deg).
# Along-track spacing (assumption): mean anomaly 0, 0.5, 1.0 deg, i.e. 6798.14 km x 0.5 deg x pi/180
# = 59.3 km apart - a SCI experiment ("much larger mean along-track separations", > ~10 km, Sec. III).
# The paper also requires non-zero radial/cross-track separation (footnote 1), which is
# negligible for power and access and is not modelled here.
spacecraft:
  - name: SWARM-EX-1
    model: ../models/swarm-ex.yaml
    orbit:
      elements: &eq2
        epoch_utc: "2024-03-20T00:00:00Z"
        semi_major_axis_km: 6798.14   # seed 000 Eq. 2
        eccentricity: 0.001           # seed 000 Eq. 2
        inclination_deg: 52.0         # seed 000 Eq. 2
        raan_deg: 45.0                # seed 000 Eq. 2
        arg_perigee_deg: 90.0         # seed 000 Eq. 2
        mean_anomaly_deg: 0.0         # seed 000 Eq. 2
        bstar: 0.0                    # assumption: no drag (differential drag is not modelled)
  - name: SWARM-EX-2
    model: ../models/swarm-ex.yaml
    orbit:
      elements:
        <<: *eq2
        mean_anomaly_deg: 0.5         # assumption: ~59 km along track from SWARM-EX-1
  - name: SWARM-EX-3
    model: ../models/swarm-ex.yaml
    orbit:
      elements:
        <<: *eq2
        mean_anomaly_deg: 1.0         # assumption: ~119 km from SWARM-EX-1
ground_stations:
  - name: boulder
    lat_deg: 40.01                    # CU Boulder / LASP, Boulder, CO
    lon_deg: -105.24
    altitude_m: 1600
    min_elevation_deg: 10             # assumption: seed 000 only says X-band downlink needs > 5 deg (Sec. V-G); 10 deg mask
    radios: [uhf, xband]
    rx_gain_dbi: 14.0                 # assumption: UHF Yagi; see the per-radio values below
    system_noise_temperature_k: 500.0 # assumption
    rx_gain_dbi_by_radio: {uhf: 14.0, xband: 45.0}              # assumption: UHF Yagi, 3.7 m X-band dish
    system_noise_temperature_k_by_radio: {uhf: 500.0, xband: 200.0}   # assumption
