"""The evaluation protocol: episodes of up to N attempts with interaction context, results, summaries."""
