# Well-formed UTF-8, one decoder for every validator of outside text.
altpilot_library(altpilot_utf8 SRCS utf8.cc)

altpilot_library(altpilot_text
  SRCS
    text_encoder.cc
    hashing_text_encoder.cc
    wordnet_text_encoder.cc
    internal/feature_hashing.cc
    internal/index_file.cc
    internal/tokenizer.cc
    internal/wordnet_lexicon.cc
  DEPS Eigen3::Eigen absl::status absl::statusor absl::synchronization altpilot_wordnet altpilot_utf8)

altpilot_test(text_encoder_test SRCS text_encoder_test.cc DEPS altpilot_text)
altpilot_test(utf8_test SRCS utf8_test.cc DEPS altpilot_utf8)
