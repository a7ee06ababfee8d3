"""What the client tests share."""

SMALL_WORLDS = "gen:0:6"  # a few generated worlds: quick to load, still varied
