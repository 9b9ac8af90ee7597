"""The scenario fuzzer (``asildrive fuzz``): the templates' parameter spaces (:mod:`.space`),
the Leaderboard's infractions as oracles and the driving-quality badness (:mod:`.oracle`), the
guided and uniform searches (:mod:`.search`), delta debugging of every failure found
(:mod:`.shrink`) and the batches on the executor with what they write (:mod:`.run`)."""
