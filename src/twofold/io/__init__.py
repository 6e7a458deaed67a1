"""Files: the twofold JSON format and atomic writes."""
