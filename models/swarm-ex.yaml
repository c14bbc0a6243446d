# SWARM-EX 3U CubeSat power model (seed 000: Fitzpatrick, Bauch, Agarwal, Palo,
# "Maximizing Mission Utility within Operational Constraints for the SWARM-EX CubeSat Mission").
#
# Every number states its source.  "assumption:" marks numbers the paper does not give.
#
# Voltage lines (Fig. 3): the printed table has merged cells; a value is printed on the
# middle row of its merged group.  Reading: 3.3 V printed on row 3 of the five rows
# EPS..PROP Electronics; 12 V printed on rows 7-8 of the four rows ADCS..UHF (TX);
# 24 V FIPEX; 15 V Langmuir Probe; 24 V FIPEX Sensor; 10.9 V printed on row 15 = middle of
# the five rows GlobalStar..Battery Heaters (the unregulated battery line).  The grouping of
# the unprinted cells is our reading of the merged table (assumption).
name: SWARM-EX
description: SWARM-EX 3U CubeSat, ConOps of seed 000 Sec. IV-V
source: "seed 000"
contingency: 0.0   # assumption: the paper's budget has a configurable contingency (Sec. VII) but states no value

components:
  - {name: EPS Board,                  power_w: 0.34,  voltage_v: 3.3,  source: "seed 000 Fig. 3"}
  - {name: CDH Board,                  power_w: 1.43,  voltage_v: 3.3,  source: "seed 000 Fig. 3"}
  - {name: GNC Processor,              power_w: 1.56,  voltage_v: 3.3,  source: "seed 000 Fig. 3"}
  - {name: GPS,                        power_w: 2.03,  voltage_v: 3.3,  source: "seed 000 Fig. 3"}
  - {name: PROP Electronics + Sensors, power_w: 0.28,  voltage_v: 3.3,  source: "seed 000 Fig. 3"}
  - {name: ADCS,                       power_w: 5.45,  voltage_v: 12,   source: "seed 000 Fig. 3"}
  - {name: ADCS Peak Power,            power_w: 9.23,  voltage_v: 12,   source: "seed 000 Fig. 3 (ADCS draw at peak; used instead of ADCS, assumption)"}
  - {name: UHF Radio (RX),             power_w: 0.37,  voltage_v: 12,   source: "seed 000 Fig. 3"}
  - {name: UHF Radio (TX),             power_w: 14.98, voltage_v: 12,   radio: uhf,   source: "seed 000 Fig. 3"}
  - {name: FIPEX,                      power_w: 7.36,  voltage_v: 24,   source: "seed 000 Fig. 3"}
  - {name: Langmuir Probe,             power_w: 0.76,  voltage_v: 15,   source: "seed 000 Fig. 3"}
  - {name: FIPEX Sensor,               power_w: 5.89,  voltage_v: 24,   source: "seed 000 Fig. 3"}
  - {name: GlobalStar,                 power_w: 6.00,  voltage_v: 10.9, source: "seed 000 Fig. 3"}
  - {name: X-Band Radio,               power_w: 15.75, voltage_v: 10.9, radio: xband, source: "seed 000 Fig. 3"}
  - {name: PROP Misc. Electronics,     power_w: 0.03,  voltage_v: 10.9, source: "seed 000 Fig. 3"}
  - {name: PROP Valves,                power_w: 8.38,  voltage_v: 10.9, source: "seed 000 Fig. 3"}
  - {name: Battery Heaters,            power_w: 13.00, voltage_v: 10.9, source: "seed 000 Fig. 3 (thermostat-driven; in no ConOps mode, assumption)"}

# The 21 operational modes of Fig. 4 (Sec. IV: "twenty-one operational modes").
# FPX1-3 are exactly Fig. 3.  The others are composed from the Fig. 3 components
# (assumption, reasoning below).  Pattern read from the timelines of Fig. 4: every timeline
# has a 6 % slot that holds the downlink mode (FPX3 / GS OPS / GS XCM / GS PROP CM with
# X-band, FPX2 / SP3 / SP5 / UHF CM2 / ADCS CM2 without), a 5 % slot (SP2 / SP4 / UHF CM3 /
# ADCS CM3) and a 1 % propulsion slot (PROP OPS / PROP CM).  We read the 6 % slot as a
# ground pass (X-band radio or, "w/o X-Band", the UHF transmitter, like FPX2 vs FPX3), and
# the 5 % slot as the GlobalStar link (the one Fig. 3 component that no FPX mode uses).
# "Bus" below = FPX1 without the FIPEX, FIPEX Sensor and Langmuir Probe:
#   EPS, CDH, GNC Processor, GPS, PROP Electronics + Sensors, ADCS, UHF RX, PROP Misc. (11.49 W).
modes:
  - name: FPX1
    components: &fpx1 [EPS Board, CDH Board, GNC Processor, GPS, PROP Electronics + Sensors, ADCS,
                       UHF Radio (RX), FIPEX, Langmuir Probe, FIPEX Sensor, PROP Misc. Electronics]
    attitude: sci
    attitude_options: {psi_deg: 30, downlink: false}   # seed 000 Sec. V-N: FPX1 psi = 30 deg cone off ram, maximise Sun pointing; flown as the improved SCI profile of Sec. V-G (Alg. 1-2: no roll-over for beta < 20 deg, Eq. 18; -Z on ram and the array on zenith in eclipse), the profile of the SCI timelines (Table 7 P_SCI); X-band branch off (no transmitter in this mode)
    collects: true                    # FIPEX + LP measuring
    science: {rate_bps: 2000, value_per_bit: 1.0, when: dayside}   # assumption: FIPEX + LP at a few kbit/s (data.collection_rate_bps); seed 000 footnote 3: FIPEX measures valuable data only on the dayside; value 1 = the reference unit
    source: "seed 000 Fig. 3 (25.51 W)"
  - name: FPX2
    components: [EPS Board, CDH Board, GNC Processor, GPS, PROP Electronics + Sensors, ADCS,
                 UHF Radio (RX), UHF Radio (TX), FIPEX, Langmuir Probe, FIPEX Sensor, PROP Misc. Electronics]
    attitude: sci
    attitude_options: {psi_deg: 30, downlink: false}   # assumption: FIPEX on => the FIPEX cone in the improved SCI profile (Sec. V-G, Alg. 1-2) as FPX1; UHF is omnidirectional so no GS pointing
    collects: true
    science: {rate_bps: 2000, value_per_bit: 1.0, when: dayside}   # assumption: FIPEX + LP at a few kbit/s (data.collection_rate_bps); seed 000 footnote 3: FIPEX measures valuable data only on the dayside; value 1 = the reference unit
    source: "seed 000 Fig. 3 (40.49 W)"
  - name: FPX3
    components: [EPS Board, CDH Board, GNC Processor, GPS, PROP Electronics + Sensors, ADCS,
                 UHF Radio (RX), UHF Radio (TX), FIPEX, Langmuir Probe, FIPEX Sensor, X-Band Radio,
                 PROP Misc. Electronics]
    attitude: sci
    attitude_options: {psi_deg: 30, downlink: true}  # seed 000 Sec. V-N: psi = 30 deg cone, maximise GS pointing (Alg. 1-2, X-band above 5 deg)
    collects: true
    science: {rate_bps: 2000, value_per_bit: 1.0, when: dayside}   # assumption: FIPEX + LP at a few kbit/s (data.collection_rate_bps); seed 000 footnote 3: FIPEX measures valuable data only on the dayside; value 1 = the reference unit
    source: "seed 000 Fig. 3 (56.24 W)"
  - name: SP1
    components: [EPS Board, CDH Board, GNC Processor, GPS, PROP Electronics + Sensors, ADCS,
                 UHF Radio (RX), Langmuir Probe, PROP Misc. Electronics]
    attitude: sci
    attitude_options: {psi_deg: 45, downlink: false}   # seed 000 Sec. V-N: SP1/2 lambda = 45 deg cone off ram (LP only), in the improved SCI profile (Sec. V-G, Alg. 1-2) as FPX1
    collects: true
    science: {rate_bps: 500, value_per_bit: 0.25, when: always}    # assumption: LP-only sweeps, a quarter of the FIPEX rate, worth a quarter per bit (the atomic-oxygen density from FIPEX is the SCI objective, seed 000 Sec. III)
    source: "assumption: Bus + Langmuir Probe (LP-only science: its 45 deg lambda cone, Sec. V-N, means the FIPEX is off)"
  - name: SP2
    components: [EPS Board, CDH Board, GNC Processor, GPS, PROP Electronics + Sensors, ADCS,
                 UHF Radio (RX), Langmuir Probe, GlobalStar, PROP Misc. Electronics]
    attitude: sci
    attitude_options: {psi_deg: 45, downlink: false}   # seed 000 Sec. V-N (as SP1)
    collects: true
    science: {rate_bps: 500, value_per_bit: 0.25, when: always}    # assumption: LP-only sweeps, a quarter of the FIPEX rate, worth a quarter per bit (the atomic-oxygen density from FIPEX is the SCI objective, seed 000 Sec. III)
    source: "assumption: SP1 + GlobalStar (the 5 % slot of every SCI/OGNC timeline)"
  - name: SP3
    components: [EPS Board, CDH Board, GNC Processor, GPS, PROP Electronics + Sensors, ADCS,
                 UHF Radio (RX), UHF Radio (TX), Langmuir Probe, PROP Misc. Electronics]
    attitude: sci
    attitude_options: {psi_deg: 45, downlink: false}   # assumption: as SP1 (UHF needs no pointing)
    collects: true
    science: {rate_bps: 500, value_per_bit: 0.25, when: always}    # assumption: LP-only sweeps, a quarter of the FIPEX rate, worth a quarter per bit (the atomic-oxygen density from FIPEX is the SCI objective, seed 000 Sec. III)
    source: "assumption: SP1 + UHF TX (takes the 6 % GS OPS slot in the timelines w/o X-band, as FPX2 takes FPX3's)"
  - name: SP4
    components: [EPS Board, CDH Board, ADCS, UHF Radio (RX), GlobalStar]
    attitude: sun
    attitude_options: {secondary_target: nadir}   # as SAFE (the Safe timeline flies one attitude)
    source: "assumption: SAFE + GlobalStar (the 5 % slot of the Safe and propulsion-commissioning timelines)"
  - name: SP5
    components: [EPS Board, CDH Board, ADCS, UHF Radio (RX), UHF Radio (TX)]
    attitude: sun
    attitude_options: {secondary_target: nadir}   # as SAFE (the Safe timeline flies one attitude)
    source: "assumption: SAFE + UHF TX (the 6 % ground-pass slot of the Safe timeline, UHF only)"
  - name: GS OPS
    components: [EPS Board, CDH Board, GNC Processor, GPS, PROP Electronics + Sensors, ADCS,
                 UHF Radio (RX), UHF Radio (TX), Langmuir Probe, X-Band Radio, PROP Misc. Electronics]
    attitude: ognc
    attitude_options: {phi_deg: 30, downlink: true, lp_on: true}  # seed 000 Sec. V-K: phi-cone off zenith with X-band GS pointing; LP often on
    collects: true
    science: {rate_bps: 500, value_per_bit: 0.25, when: always}    # assumption: LP-only sweeps, a quarter of the FIPEX rate, worth a quarter per bit (the atomic-oxygen density from FIPEX is the SCI objective, seed 000 Sec. III)
    source: "assumption: SP1 + UHF TX + X-Band Radio (ground pass with X-band, FIPEX off: night side or OGNC)"
  - name: PROP OPS
    components: [EPS Board, CDH Board, GNC Processor, GPS, PROP Electronics + Sensors, ADCS,
                 UHF Radio (RX), PROP Misc. Electronics, PROP Valves]
    attitude: ram   # seed 000 Sec. V-N: "PROP OPS: 100% Ram-Pointing"
    source: "assumption: Bus + PROP Valves (a thrust arc)"
  - name: SAFE
    components: [EPS Board, CDH Board, ADCS, UHF Radio (RX)]
    attitude: sun   # seed 000 Sec. V-D and VI: Safe Mode orbit is 100 % Sun-pointing
    attitude_options: {secondary_target: nadir}   # assumption: the paper names only "100 % Sun-Pointing" (Sec. V-D); the roll about the Sun line is STK's "Sun alignment with nadir constraint" with the 3U long axis (-Z) toward nadir.  It is the roll that reproduces Table 8 at beta_min (354.1 vs 354.3 %, docs/modelling.md); power is unchanged (-Y stays on the Sun)
    source: "assumption: EPS + CDH + ADCS (to hold Sun pointing) + UHF RX (to listen); GNC, GPS, propulsion off"
  - name: PHX
    components: [EPS Board, CDH Board, UHF Radio (RX)]
    attitude: tumble   # seed 000 footnote 2: no attitude control, tumbling
    source: "seed 000 footnote 2: only CDH, EPS and UHF receiver operational"
  - name: UHF CM1
    components: [EPS Board, CDH Board, ADCS, UHF Radio (RX)]
    attitude: tumble
    source: "assumption: first commissioning after deployment; ADCS on (detumbling) but not yet commissioned, so no pointing is credited for power"
  - name: UHF CM2
    components: [EPS Board, CDH Board, ADCS, UHF Radio (RX), UHF Radio (TX)]
    attitude: tumble
    source: "assumption: UHF CM1 + UHF TX (6 % ground-pass slot)"
  - name: UHF CM3
    components: [EPS Board, CDH Board, ADCS, UHF Radio (RX), GlobalStar]
    attitude: tumble
    source: "assumption: UHF CM1 + GlobalStar (5 % slot)"
  - name: ADCS CM1
    components: [EPS Board, CDH Board, GNC Processor, GPS, ADCS Peak Power, UHF Radio (RX)]
    attitude: sun
    source: "assumption: ADCS checkout at peak draw (ADCS Peak Power instead of ADCS), GPS and GNC processor for attitude/orbit knowledge; Sun pointing once the ADCS holds"
  - name: ADCS CM2
    components: [EPS Board, CDH Board, GNC Processor, GPS, ADCS Peak Power, UHF Radio (RX), UHF Radio (TX)]
    attitude: sun
    source: "assumption: ADCS CM1 + UHF TX (6 % slot)"
  - name: ADCS CM3
    components: [EPS Board, CDH Board, GNC Processor, GPS, ADCS Peak Power, UHF Radio (RX), GlobalStar]
    attitude: sun
    source: "assumption: ADCS CM1 + GlobalStar (5 % slot)"
  - name: GS XCM
    components: [EPS Board, CDH Board, GNC Processor, GPS, ADCS Peak Power, UHF Radio (RX), X-Band Radio]
    attitude: gs-track
    attitude_options: {axis: xband}   # X-band patch (+Y) to the ground station
    source: "assumption: ADCS CM1 + X-Band Radio (X-band commissioning pass)"
  - name: GS PROP CM
    components: [EPS Board, CDH Board, ADCS, UHF Radio (RX), X-Band Radio]
    attitude: gs-track
    attitude_options: {axis: xband}
    source: "assumption: SAFE + X-Band Radio (ground pass of the propulsion-commissioning orbit w/ X-band)"
  - name: PROP CM
    components: [EPS Board, CDH Board, GNC Processor, GPS, PROP Electronics + Sensors, ADCS,
                 UHF Radio (RX), PROP Misc. Electronics, PROP Valves]
    attitude: ram
    source: "assumption: as PROP OPS (a commissioning thrust arc, ram pointing)"

# The 13 orbital timelines of Fig. 4, segments in the printed order.  Blank duty cells are
# inferred from the rule "the summation of the duty cycles ... is always 100%" (Sec. IV)
# and from the matching column of the sister timeline; each is marked "inferred".
timelines:
  - name: SCI Orbit w/ X-Band (GS dayside)
    source: "seed 000 Fig. 4 and Fig. 17"
    segments: [{mode: FPX1, duty_pct: 24}, {mode: FPX3, duty_pct: 6}, {mode: SP1, duty_pct: 64},
               {mode: SP2, duty_pct: 5}, {mode: PROP OPS, duty_pct: 1}]
  - name: SCI Orbit w/o X-Band (GS dayside)
    source: "seed 000 Fig. 4; SP2 5 % and PROP OPS 1 % blank in the table: inferred (sum to 100, as in the w/ X-band column)"
    segments: [{mode: FPX1, duty_pct: 24}, {mode: FPX2, duty_pct: 6}, {mode: SP1, duty_pct: 64},
               {mode: SP2, duty_pct: 5}, {mode: PROP OPS, duty_pct: 1}]
  - name: SCI Orbit w/ X-Band (GS nightside)
    source: "seed 000 Fig. 4"
    segments: [{mode: SP1, duty_pct: 20}, {mode: GS OPS, duty_pct: 6}, {mode: PROP OPS, duty_pct: 1},
               {mode: SP2, duty_pct: 5}, {mode: SP1, duty_pct: 38}, {mode: FPX1, duty_pct: 30}]
  - name: SCI Orbit w/o X-Band (GS nightside)
    source: "seed 000 Fig. 4; SP3 blank: inferred 6 % (sum to 100)"
    segments: [{mode: SP1, duty_pct: 20}, {mode: SP3, duty_pct: 6}, {mode: PROP OPS, duty_pct: 1},
               {mode: SP2, duty_pct: 5}, {mode: SP1, duty_pct: 38}, {mode: FPX1, duty_pct: 30}]
  # OGNC timelines re-use the SP modes; their attitude is the OGNC phi = 30 deg cone off zenith
  # (seed 000 Sec. V-J/K), given here as a per-segment override of the mode's SCI attitude.
  - name: OGNC Orbit w/ X-Band
    source: "seed 000 Fig. 4"
    segments:
      - {mode: SP1, duty_pct: 20, attitude: phi-cone, attitude_options: {phi_deg: 30, lp_on: true}}
      - {mode: GS OPS, duty_pct: 6}
      - {mode: PROP OPS, duty_pct: 1}
      - {mode: SP2, duty_pct: 5, attitude: phi-cone, attitude_options: {phi_deg: 30, lp_on: true}}
      - {mode: SP1, duty_pct: 68, attitude: phi-cone, attitude_options: {phi_deg: 30, lp_on: true}}
  - name: OGNC Orbit w/o X-Band
    source: "seed 000 Fig. 4; SP3 blank: inferred 6 % (sum to 100)"
    segments:
      - {mode: SP1, duty_pct: 20, attitude: phi-cone, attitude_options: {phi_deg: 30, lp_on: true}}
      - {mode: SP3, duty_pct: 6, attitude: phi-cone, attitude_options: {phi_deg: 30, lp_on: true}}
      - {mode: PROP OPS, duty_pct: 1}
      - {mode: SP2, duty_pct: 5, attitude: phi-cone, attitude_options: {phi_deg: 30, lp_on: true}}
      - {mode: SP1, duty_pct: 68, attitude: phi-cone, attitude_options: {phi_deg: 30, lp_on: true}}
  - name: Safe Mode Orbit
    source: "seed 000 Fig. 4"
    segments: [{mode: SAFE, duty_pct: 20}, {mode: SP5, duty_pct: 6}, {mode: SP4, duty_pct: 5},
               {mode: SAFE, duty_pct: 69}]
  - name: Phoenix Mode Orbit
    source: "seed 000 Fig. 4"
    segments: [{mode: PHX, duty_pct: 100}]
  - name: UHF Commissioning Orbit
    source: "seed 000 Fig. 4"
    segments: [{mode: UHF CM1, duty_pct: 20}, {mode: UHF CM2, duty_pct: 6}, {mode: UHF CM3, duty_pct: 5},
               {mode: UHF CM1, duty_pct: 69}]
  - name: ADCS Commissioning Orbit
    source: "seed 000 Fig. 4"
    segments: [{mode: ADCS CM1, duty_pct: 20}, {mode: ADCS CM2, duty_pct: 6}, {mode: ADCS CM3, duty_pct: 5},
               {mode: ADCS CM1, duty_pct: 69}]
  - name: X-Band Commissioning Orbit
    source: "seed 000 Fig. 4"
    segments: [{mode: ADCS CM1, duty_pct: 20}, {mode: GS XCM, duty_pct: 6}, {mode: ADCS CM3, duty_pct: 5},
               {mode: ADCS CM1, duty_pct: 69}]
  - name: Propulsion Commissioning Orbit w/ X-Band
    source: "seed 000 Fig. 4"
    segments: [{mode: SAFE, duty_pct: 20}, {mode: GS PROP CM, duty_pct: 6}, {mode: PROP CM, duty_pct: 1},
               {mode: SP4, duty_pct: 5}, {mode: SAFE, duty_pct: 68}]
  - name: Propulsion Commissioning Orbit w/o X-Band
    source: "seed 000 Fig. 4; the 6 % mode name is blank in the table: inferred SP5 (the UHF-only pass of the Safe timeline, as 'w/o X-Band' elsewhere)"
    segments: [{mode: SAFE, duty_pct: 20}, {mode: SP5, duty_pct: 6}, {mode: PROP CM, duty_pct: 1},
               {mode: SP4, duty_pct: 5}, {mode: SAFE, duty_pct: 68}]

  # Orbits without a ground pass.  Every timeline of Fig. 4 has a 6 % ground-pass slot, but the
  # Boulder station sees about 5 of the 15 daily orbits; on the others a radio slot has nothing
  # to talk to.  assumption: these three fly their Fig. 4 timeline with the 6 % pass slot given
  # to the segment before it (the GlobalStar 5 % slot needs no station).
  - name: SCI Orbit (no pass)
    source: "assumption: SCI Orbit w/ X-Band (GS dayside) with its FPX3 6 % flown as FPX1"
    segments: [{mode: FPX1, duty_pct: 30}, {mode: SP1, duty_pct: 64}, {mode: SP2, duty_pct: 5},
               {mode: PROP OPS, duty_pct: 1}]
  - name: OGNC Orbit (no pass)
    source: "assumption: OGNC Orbit w/ X-Band with its GS OPS 6 % flown as SP1"
    segments:
      - {mode: SP1, duty_pct: 26, attitude: phi-cone, attitude_options: {phi_deg: 30, lp_on: true}}
      - {mode: PROP OPS, duty_pct: 1}
      - {mode: SP2, duty_pct: 5, attitude: phi-cone, attitude_options: {phi_deg: 30, lp_on: true}}
      - {mode: SP1, duty_pct: 68, attitude: phi-cone, attitude_options: {phi_deg: 30, lp_on: true}}
  - name: Safe Mode Orbit (no pass)
    source: "assumption: Safe Mode Orbit with its SP5 6 % flown as SAFE"
    segments: [{mode: SAFE, duty_pct: 26}, {mode: SP4, duty_pct: 5}, {mode: SAFE, duty_pct: 69}]

# Rules of the ConOps timeline planner (swarmsched conops).
mission_rules:
  groups:
    SCI: [SCI Orbit w/ X-Band (GS dayside), SCI Orbit w/o X-Band (GS dayside), SCI Orbit w/ X-Band (GS nightside),
          SCI Orbit w/o X-Band (GS nightside), SCI Orbit (no pass)]
    OGNC: [OGNC Orbit w/ X-Band, OGNC Orbit w/o X-Band, OGNC Orbit (no pass)]
    SAFE: [Safe Mode Orbit, Safe Mode Orbit (no pass)]
    COMMISSIONING: [Phoenix Mode Orbit, UHF Commissioning Orbit, ADCS Commissioning Orbit, X-Band Commissioning Orbit,
                    Propulsion Commissioning Orbit w/ X-Band, Propulsion Commissioning Orbit w/o X-Band]
  min_share:
    - {group: SCI, min_per_day: 1}      # assumption: the SCI experiment flies every spacecraft at least one SCI orbit a day
  max_run:
    - {group: SCI, max_consecutive: 12}  # assumption: at least one non-SCI orbit every 13 (OGNC relative navigation, housekeeping)
    - {group: COMMISSIONING, max_consecutive: 1}   # assumption: commissioning timelines are one-off orbits, not a steady state
  swarm_pairs:
    # seed 000 Sec. VI: during a drag expansion one spacecraft stays low-drag (SCI, psi-cone) and one
    # high-drag (Safe, Sun-pointing, Table 8).  assumption: one 3-orbit manoeuvre from the 5th orbit.
    - {low: SCI, high: SAFE, from_orbit: 4, orbits: 3}
  source: "assumption (see comments); seed 000 Sec. IV and VI"

body_frame:                    # seed 000 Fig. 1 and Sec. V
  instrument_axis: [0, 0, -1]  # FIPEX/LP: body -Z is pointed within the cone off ram (Sec. V-E, footnote 6)
  array_normal: [0, -1, 0]     # solar array area vector A = -A Y (Sec. V-E)
  gnss_axis: [0, -1, 0]        # GNSS patch on the -Y face, in the plane of the array (Sec. V-I)
  source: "seed 000 Fig. 1"

solar_array:                   # seed 000 Table 2 (SWARM-EX row), 7-7-6-7-7 co-planar (CP) on -Y
  cell_peak_power_w: 1.18      # seed 000 Table 2, P_max (AM0)
  cell_efficiency: 0.322       # seed 000 Table 2, eta = 32.2 %
  irradiance_w_m2: 1366.0      # seed 000 Eq. 1 (solar constant; used only by area-based panels)
  temperature_coefficient_per_c: -0.0022   # assumption: typical triple-junction GaAs power coefficient (-0.22 %/C); the paper lists it as a budget input only (Sec. VII)
  reference_temperature_c: 28.0            # assumption: the AM0 rating temperature of space cells (28 C)
  cell_temperature_c: 28.0                 # assumption: operate at the rating temperature (no thermal derate) unless a study sets it
  degradation_per_year: 0.0275             # assumption: ~2.75 %/yr LEO radiation fade of triple-junction cells; the paper gives "yearly degradation" as an input without a value (Sec. VII)
  panels:                      # seed 000 Table 2: 4 wing arrays x 7 cells + 1 body array x 6 cells (footnote 9: 6 body cells)
    - {name: wing-1, normal_body: [0, -1, 0], cells: 7, kind: wing, source: "seed 000 Table 2"}
    - {name: wing-2, normal_body: [0, -1, 0], cells: 7, kind: wing, source: "seed 000 Table 2"}
    - {name: body,   normal_body: [0, -1, 0], cells: 6, kind: body, source: "seed 000 Table 2, footnote 9"}
    - {name: wing-3, normal_body: [0, -1, 0], cells: 7, kind: wing, source: "seed 000 Table 2"}
    - {name: wing-4, normal_body: [0, -1, 0], cells: 7, kind: wing, source: "seed 000 Table 2"}
  reference:                   # seed 000 Table 2, STK cubesat_3u.dae row, for the Eq. 4 scaling
    cell_peak_power_w: 1.03
    cell_efficiency: 0.28
    wing_cells: 7
    body_cells: 7
    wing_panels: 2
    body_panels: 1
    source: "seed 000 Table 2 (STK) and Eq. 4"
  source: "seed 000 Table 2, Sec. V-B"

battery:
  capacity_wh: 77.0            # assumption: the paper gives no capacity (an input of its budget, Sec. VII). 8 x 18650 Li-ion cells (2S4P) x 2.6 Ah x 3.7 V = 77 Wh, a common 3U pack; it must carry ~20 W through a ~36 min eclipse (~12 Wh) with margin
  min_soc: 0.2                 # assumption: 80 % maximum depth of discharge, the usual Li-ion life limit (RAX uses the same, seed 002 Sec. IV-C)
  initial_soc: 1.0             # assumption: start full (seed 000 Sec. VII: SoC must return to 100 %)
  charge_efficiency: 0.95      # assumption: Li-ion charge efficiency incl. regulator
  discharge_efficiency: 0.95   # assumption: Li-ion discharge efficiency incl. regulator
  degradation_per_year: 0.03   # assumption: ~3 %/yr capacity fade at shallow LEO cycling; the budget takes "yearly degradation" as an input (Sec. VII)
  source: "assumption (see comments)"

radios:
  - name: uhf
    band: UHF
    frequency_hz: 437.0e6      # assumption: amateur-satellite UHF allocation 435-438 MHz used by CubeSats; the paper names only "a low-rate UHF radio" (Sec. III)
    transmitter: UHF Radio (TX)   # seed 000 Fig. 3 (14.98 W transmitting)
    rates_bps: [9600]          # assumption: a typical CubeSat UHF rate (GMSK 9k6)
    rf_power_w: 1.0            # assumption: 1 W RF out
    antenna_gain_dbi: 0.0      # assumption: deployable monopole/dipole, omnidirectional
    line_loss_db: 1.0          # assumption
    required_ebn0_db: 10.0     # assumption: GMSK at BER 1e-5 with margin
    source: "seed 000 Sec. III, Fig. 3; link terms are assumptions"
  - name: xband
    band: X
    frequency_hz: 8.2e9        # assumption: centre of the 8.025-8.4 GHz EESS downlink band; a downlink-only radio (Sec. III)
    transmitter: X-Band Radio  # seed 000 Fig. 3 (15.75 W)
    boresight_body: [0, 1, 0]  # seed 000 Fig. 1 and Sec. V-G: X-band patch on +Y, antiparallel to the array normal
    rates_bps: [1.0e6, 5.0e6, 12.5e6]   # assumption: typical CubeSat X-band transmitter rate steps
    rf_power_w: 2.0            # assumption: 2 W RF out (15.75 W DC)
    antenna_gain_dbi: 6.0      # assumption: single patch antenna
    line_loss_db: 1.0          # assumption
    required_ebn0_db: 10.0     # assumption
    setup_energy_j: 472.5      # assumption: 30 s of transmitter warm-up at its 15.75 W draw (seed 000 Fig. 3) before the pass
    min_pass_s: 120.0          # assumption: a pass with less than 2 min in view is not worth the slew and warm-up
    source: "seed 000 Sec. III, Fig. 1, Fig. 3; rates, link terms and pass overheads are assumptions"

# Drag geometry (seed 000 Sec. VI, Eq. 21).  The paper gives no dimensions or mass.
# assumption: a 3U CubeSat body of 100 x 100 x 340.5 mm (CubeSat Design Specification rev. 14),
# long axis Z (the FIPEX/LP on -Z look into ram through the small end face), and four
# deployed wings of 100 x 340.5 mm (one 3U side each, holding the 7 cells of Table 2), in the
# plane of the -Y face (Table 2: co-planar), each two faces (front and back).
drag:
  drag_coefficient: 2.2        # assumption: the usual free-molecular flat-plate C_D for LEO; cancels in dB
  mass_kg: 4.0                 # assumption: the CDS 3U mass limit; cancels in dB (same spacecraft)
  faces:
    - {name: "+X",  normal_body: [1, 0, 0],  area_m2: 0.03405}
    - {name: "-X",  normal_body: [-1, 0, 0], area_m2: 0.03405}
    - {name: "+Y",  normal_body: [0, 1, 0],  area_m2: 0.03405}
    - {name: "-Y",  normal_body: [0, -1, 0], area_m2: 0.03405}
    - {name: "+Z",  normal_body: [0, 0, 1],  area_m2: 0.01}
    - {name: "-Z",  normal_body: [0, 0, -1], area_m2: 0.01}
    - {name: "wings -Y (cells)", normal_body: [0, -1, 0], area_m2: 0.1362}   # 4 x 0.1 x 0.3405 m
    - {name: "wings +Y (back)",  normal_body: [0, 1, 0],  area_m2: 0.1362}
  source: "seed 000 Sec. VI (Eq. 21); dimensions and mass are assumptions (see comment)"

data:
  collection_rate_bps: 2000.0        # assumption: FIPEX + LP low-rate in-situ science (a few kbit/s); not given in seed 000
  processing_rate_bps: 0.0           # assumption: no on-board processing step modelled for SWARM-EX
  processing_power_w: 0.0
  raw_buffer_bits: 1.0e12            # assumption: effectively unlimited flash
  downlink_buffer_bits: 1.0e12
  source: "assumption"
