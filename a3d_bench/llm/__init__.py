"""The LLM-guided baseline's parts (methods/llm.py puts them together): the paper's prompt
(prompt.py), the answer parser (parse.py), an OpenAI-compatible chat client with retries, a
request budget and an answer cache (client.py), and the four camera views with their position and
segmentation maps that turn an answered pixel into a point on the base part (views.py)."""
