"""The learning stage (workflow/rules/learning.smk): the learning ablation behind the training recipe.

Empty on purpose: importing one stage imports no other (each rule's code hash covers its own stage).
"""
