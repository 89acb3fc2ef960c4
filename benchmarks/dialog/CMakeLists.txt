# Understanding on held-out phrasings (intent and grounding accuracy, questions per task),
# then parse and grounding speed. Data: heldout_phrasings.tsv over bench_floor.tsv.
cobot_library(cobot_dialog_bench_data SRCS bench_data.cc DEPS cobot_dialog)
cobot_benchmark(dialog_benchmark SRCS dialog_benchmark.cc DEPS cobot_dialog cobot_dialog_bench_data)
# The intent model (robot/dialog/intent_model.h): cross-validation on its corpus, the held-out
# phrasings, calibration and a confusion matrix, against the grammar's intents.
cobot_benchmark(intent_benchmark SRCS intent_benchmark.cc DEPS cobot_dialog cobot_dialog_bench_data CLI11::CLI11)
