# Understanding on held-out phrasings (intent and grounding accuracy, questions per task),
# then parse and grounding speed. Data: heldout_phrasings.tsv over bench_floor.tsv.
cobot_benchmark(dialog_benchmark SRCS dialog_benchmark.cc DEPS cobot_dialog)
