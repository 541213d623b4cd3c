duration_s: 5
log_rate_hz: 3
