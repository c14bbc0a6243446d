# RAX (Radio Aurora eXplorer) 3U CubeSat, as modelled in seed 002 (Spangelo & Cutler),
# Appendix A Table 1 and Sec. IV-C.  "assumption:" marks numbers the paper does not give.
name: RAX
description: Radio Aurora eXplorer, seed 002 Appendix A
source: "seed 002 Appendix A, Table 1; Sec. IV-C"
contingency: 0.0            # seed 002 uses the table powers as they are

components:
  - {name: Bus,        power_w: 3.47, source: "seed 002 Table 1: P_op, power for nominal operations (constant, Sec. III)"}
  - {name: Processor,  power_w: 2.5,  source: "seed 002 Table 1: P_pr, power for data processing"}
  - {name: UHF TX,     power_w: 3.2,  radio: uhf,   source: "seed 002 Table 1 P_dl and Sec. IV-C: both radios need 3.2 W"}
  - {name: S-band TX,  power_w: 3.2,  radio: sband, source: "seed 002 Table 1 P_dl and Sec. IV-C: both radios need 3.2 W"}

# Attitude: RAX is passively magnetically stabilised (a permanent magnet aligns the long
# axis with the geomagnetic field; hysteresis rods damp it), so it does not point its
# faces at the Sun.  assumption: "tumble" (orbit-average over random attitude) is the
# closest of our profiles; seed 002 Eq. 5 sums cos(kappa) over faces without an attitude law.
# Tumbling, the four 212.8 cm^2 faces give 6.98 W in sunlight (mean projected area of the cells
# = one face).  The day-mean power Eq. 16 needs (5.43 W, implied by Sec. V-A's 303 Mbit/day) is
# met by the orbit plane of instances/rax-1day.yaml (78.9 % sunlit), not by a brighter attitude.
modes:
  - {name: nominal,        components: [Bus],            attitude: tumble, source: "seed 002 Sec. III: P_op always on"}
  - {name: collect,        components: [Bus],            attitude: tumble, collects: true,
     source: "seed 002 Sec. III: collection energy is neglected (inside P_op)"}
  - {name: process,        components: [Bus, Processor], attitude: tumble, processes: true, source: "seed 002 Table 1: P_op + P_pr"}
  - {name: downlink-uhf,   components: [Bus, UHF TX],    attitude: tumble, source: "seed 002 Table 1: P_op + P_dl"}
  - {name: downlink-sband, components: [Bus, S-band TX], attitude: tumble, source: "seed 002 Table 1: P_op + P_dl"}

timelines:
  - name: nominal
    segments: [{mode: nominal, duty_pct: 100}]
    source: "assumption: RAX has no fixed orbital ConOps; the scheduler picks modes"

body_frame:                     # assumption: 3U body axes, Z along the long axis
  instrument_axis: [0, 0, 1]    # assumption: radar receiver antennas along the long axis (magnetic-field aligned)
  array_normal: [1, 0, 0]       # assumption: one of the four long faces (all four carry cells)
  source: "assumption"

solar_array:
  # Power per face = eta_sol * S * P_sd * cos(kappa) (seed 002 Eq. 5).
  cell_efficiency: 0.24         # seed 002 Table 1: eta_sol
  irradiance_w_m2: 1367.0       # seed 002 Table 1: P_sd, solar spectral density
  temperature_coefficient_per_c: 0.0   # seed 002 has no temperature term
  degradation_per_year: 0.0            # seed 002 has no degradation term
  panels:                       # seed 002 Table 1: S = 212.8 cm^2 on one face; assumption: the four long faces of the 3U carry cells
    - {name: +X, normal_body: [1, 0, 0],  area_m2: 0.02128, source: "seed 002 Table 1 (212.8 cm^2)"}
    - {name: -X, normal_body: [-1, 0, 0], area_m2: 0.02128, source: "seed 002 Table 1 (212.8 cm^2)"}
    - {name: +Y, normal_body: [0, 1, 0],  area_m2: 0.02128, source: "seed 002 Table 1 (212.8 cm^2)"}
    - {name: -Y, normal_body: [0, -1, 0], area_m2: 0.02128, source: "seed 002 Table 1 (212.8 cm^2)"}
  source: "seed 002 Table 1, Eq. 5"

battery:
  # seed 002 Table 1 prints "117.22 MJoules": a typo for kJ.  117.22 MJ = 32.6 kWh would be a
  # car battery, and the text (Sec. IV-C) gives the floor as 94 kJ, 80 % of 117.22 kJ.
  capacity_wh: 32.561           # 117.22 kJ / 3600 J/Wh (seed 002 Table 1, E_bat, read as kJ)
  min_soc: 0.80191              # 94 kJ / 117.22 kJ (seed 002 Sec. IV-C: minimum allowable battery value 94 kJ)
  initial_soc: 1.0              # seed 002 Sec. III: "E_0 = E_bat" (full at t_o; D_0 = 0 is the builder's empty buffers)
  charge_efficiency: 0.8        # seed 002 Table 1: eta_s, energy storage efficiency
  discharge_efficiency: 0.8     # seed 002 Table 1: eta_x, energy extraction efficiency
  degradation_per_year: 0.0     # seed 002 has no fade (one-day study)
  source: "seed 002 Table 1, Sec. IV-C"

radios:
  - name: uhf
    band: UHF
    frequency_hz: 437.0e6       # seed 002 Sec. IV-C: "approximately 430-440 MHz"; 437 MHz is assumption within it
    transmitter: UHF TX
    rates_bps: [9600]           # seed 002 Sec. IV-C and V-A: 9600 bit/s to Ann Arbor
    f_dr: 1.0                   # seed 002 Sec. V-B-1: nominal data-rate factor
    setup_energy_j: 0.0         # seed 002 has no per-pass overhead
    source: "seed 002 Sec. IV-C"
  - name: sband
    band: S
    frequency_hz: 2.4e9         # seed 002 Sec. IV-C: SRI "has sufficient gain at 2.4 GHz"
    transmitter: S-band TX
    rates_bps: [115200]         # seed 002 Sec. IV-C: maximum radio data rate 115.2 kbit/s
    f_dr: 1.0
    setup_energy_j: 0.0
    source: "seed 002 Sec. IV-C"

data:
  collection_rate_bps: 32.0e6   # seed 002 Table 1: R_col
  processing_rate_bps: 11100    # seed 002 Table 1: R_pr (11.1 kbit/s)
  processing_power_w: 2.5       # seed 002 Table 1: P_pr; the same 2.5 W as the Processor component (K_pr = 2.5 W / 11.1 kbit/s, Eq. 15) - draw it once
  raw_buffer_bits: 1.0e12       # assumption: seed 002 gives no buffer limit
  downlink_buffer_bits: 1.0e12  # assumption: seed 002 gives no buffer limit
  source: "seed 002 Table 1"
