# Fees of the 30 X-band candidates of x-band-30.geojson, for `swarmsched network` (docs/network.md).
# Where the numbers come from:
# * AWS: AWS Ground Station's published price list (aws.amazon.com/ground-station/pricing):
#   wideband (X-band) on-demand 22 USD per minute; no integration, set-up or monthly fee.
# * KSAT, Leaf Space, Atlas, SSC publish no price list.  assumption: one value inside each range
#   of gsopt's ScenarioGenerator (sisl/ground-station-optimizer gsopt/scenarios.py: integration
#   50k-200k, set-up 10k-100k, licence 1k-5k per satellite, monthly 200-5000 USD per station,
#   per pass 25-175 USD or per minute 5-35 USD), lower for the smaller networks.
providers:
  KSAT:
    integration_usd: 100000
    setup_usd: 20000
    per_satellite_usd: 2000
    monthly_usd: 2500
    per_pass_usd: 100
  Leaf Space:
    integration_usd: 50000
    setup_usd: 10000
    per_satellite_usd: 1000
    monthly_usd: 1000
    per_pass_usd: 50
  AWS:
    integration_usd: 0
    per_minute_usd: 22
  Atlas:
    integration_usd: 60000
    setup_usd: 10000
    per_satellite_usd: 1000
    monthly_usd: 500
    per_minute_usd: 10
  SSC:
    integration_usd: 80000
    setup_usd: 15000
    per_satellite_usd: 2000
    monthly_usd: 2000
    per_pass_usd: 120
