"""The regimes `jamana classify` names, in the order of the tables, and their colours in
every figure."""
REGIMES = ["Flow", "Flow & Jam", "Slip & Jam", "Jam"]
COLOURS = {"Flow": "#1f77b4", "Flow & Jam": "#2ca02c", "Slip & Jam": "#ff7f0e", "Jam": "#d62728",
           "Undecided": "#7f7f7f"}
