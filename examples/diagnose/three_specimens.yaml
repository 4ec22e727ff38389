# An overlay for the example folder: three virtual specimens per pellet (the mid-size
# configuration makes one), as the paper averaged several trials per pellet.
gap:
  virtual:
    n_trials: 3
