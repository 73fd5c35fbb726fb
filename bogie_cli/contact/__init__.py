"""bogie_cli.contact"""
