# Host tools: telemetry decoder, evaluation.
