"""swarmsched.comms: link budget (bits per joule, rates, Shannon form)."""
from swarmsched.comms.link import (
    bits_per_joule,
    db_to_linear,
    discrete_rate_bps,
    fixed_rate_bits_per_joule,
    free_space_loss_db,
    linear_to_db,
    scale_data_rate,
    shannon_rate_bps,
    shannon_snr_per_w,
    snr_limited_rate_bps,
)

__all__ = [
    "bits_per_joule", "db_to_linear", "discrete_rate_bps", "fixed_rate_bits_per_joule",
    "free_space_loss_db", "linear_to_db", "scale_data_rate", "shannon_rate_bps",
    "shannon_snr_per_w", "snr_limited_rate_bps",
]
