# back diagonal crawl, step frequency 0.5 Hz, duty factor 0.7 (reference/aliengo.md: at 0.7 two legs
# swing together for 0.1 s of each step; at 0.8 exactly one leg swings).
gait:
  type: back_diagonal_crawl
  step_frequency_hz: 0.5
  duty_factor: 0.7
  swing_apex_m: 0.08
