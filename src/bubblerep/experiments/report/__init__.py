"""The report stage (workflow/rules/report.smk): the paper's claims against ours.

Empty on purpose: importing one stage imports no other (each rule's code hash covers its own stage).
"""
