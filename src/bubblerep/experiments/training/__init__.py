"""The training stage (workflow/rules/training.smk): the run sets every training job comes from, and the jobs' folders.

Empty on purpose: importing one stage imports no other (each rule's code hash covers its own stage).
"""
