# Kind "lunar": a spacecraft about the Moon on the full force model, maintained by a strategy.
target_sources(perilune_kinds PRIVATE lunar_inputs.cpp lunar_initial_state.cpp lunar_cost.cpp lunar_kind.cpp lunar_columns.cpp lunar_models.cpp lunar_flight.cpp
                                      lunar_coverage.cpp tuning.cpp tuned_campaign.cpp tuning_horizon.cpp frozen_averaging.cpp lunar_key_docs.cpp)
