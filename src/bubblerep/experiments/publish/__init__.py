"""The publish stage (workflow/rules/publish.smk): a finished run into docs/ and models/, and the digests.

Empty on purpose: importing one stage imports no other (each rule's code hash covers its own stage).
"""
