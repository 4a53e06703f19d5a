"""The evaluate stage (workflow/rules/evaluate.smk): the controllers on the map, the case study, their table.

Empty on purpose: importing one stage imports no other (each rule's code hash covers its own stage).
"""
