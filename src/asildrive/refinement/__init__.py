"""The offline LLM loop (never imported by the runtime): summaries, critique, review, rules."""
