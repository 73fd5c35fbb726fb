"""bogie_cli.vehicle"""
