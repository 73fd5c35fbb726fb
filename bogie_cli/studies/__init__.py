"""bogie_cli.studies"""
