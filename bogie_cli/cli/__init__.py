"""bogie_cli.cli"""
